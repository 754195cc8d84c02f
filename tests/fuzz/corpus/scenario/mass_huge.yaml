version: 1
object_classes: [{name: dip, role: dip, shape: cylinder, mass: 1.0e300}, {name: place, mass: 1.0e-12}]
