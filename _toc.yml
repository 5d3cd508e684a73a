# Table of contents: the paper's order, one chapter per part.
format: jb-book
root: book/intro
chapters:
  - file: book/formulation
  - file: book/displacement
  - file: book/energy
  - file: book/frictionless_objects
  - file: book/friction_objects
  - file: book/examples
  - file: book/verification
  - file: book/api
  - file: book/bibliography
