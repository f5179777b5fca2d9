<?xml version="1.0"?>
<!DOCTYPE grainlab [
 <!ENTITY a "lol">
 <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
 <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
]>
<grainlab><experiment>&c;</experiment></grainlab>
