<?xml version="1.0"?>
<thing><link name="a"/></thing>
