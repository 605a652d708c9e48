# Bad input: no grasp source is registered under this name.
name: bad_generator
scene: models/scenes/cup.xml
generator: {name: telepathy}
