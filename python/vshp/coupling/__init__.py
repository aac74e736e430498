"""Coupling VSHP.fmu with Generator.fmu outside one FMU: the external shaft in Python,
the SSP system run by FMPy and the HELICS federation (docs/coupling.md)."""
