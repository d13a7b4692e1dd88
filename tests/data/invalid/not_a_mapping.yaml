# invalid: the top level is a list
- terminal
- cranes
