# expect: table.height: must exceed the table's thickness (the floor is at z = -height)
version: 1
table: {height: 0.02}
