# expect: 3:18: arrivals.area: unknown fixture 'tray'
version: 1
arrivals: {area: tray}
