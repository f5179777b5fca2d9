<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE grainlab [
  <!ENTITY name "corpus">
]>
<grainlab>
  <experiment>&name;</experiment>
</grainlab>
