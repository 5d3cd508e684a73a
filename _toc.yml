# Table of contents: the paper's order, one chapter per part; then what goes beyond it.
format: jb-book
root: book/intro
parts:
  - caption: Reading the book
    chapters:
      - file: book/notation
  - caption: The paper
    chapters:
      - file: book/formulation
      - file: book/displacement
      - file: book/energy
      - file: book/frictionless_objects
      - file: book/friction_objects
      - file: book/examples
      - file: book/verification
  - caption: Beyond the paper
    chapters:
      - file: book/eigenvalues
      - file: book/design
      - file: book/flat_contacts
      - file: book/dynamics
  - caption: For courses
    chapters:
      - file: book/exercises
      - file: book/instructors
  - caption: Reference
    chapters:
      - file: book/api
      - file: book/bibliography
