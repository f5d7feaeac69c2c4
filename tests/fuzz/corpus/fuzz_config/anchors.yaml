base: &b {a: 1, b: [1, 2, 3]}
derived:
  <<: *b
  c: "text"
  d: ~
  e: true
list:
  - {x: 1}
  - [2, 3]
