# Bad input: the top level is a list, not a map.
- scene: cup.xml
- trials: 3
