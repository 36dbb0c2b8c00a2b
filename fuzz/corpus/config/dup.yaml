site:
  name: a
  name: b
