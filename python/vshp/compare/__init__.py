"""Bit-for-bit comparison of two builds of VSHP.fmu (`plant`) or Generator.fmu
(`converter`) at their common interface."""
