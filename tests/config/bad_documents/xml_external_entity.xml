<?xml version="1.0"?>
<!DOCTYPE grainlab SYSTEM "file:///etc/passwd">
<grainlab><experiment>x</experiment></grainlab>
