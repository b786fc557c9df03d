"""Validation against published reference data: readers (``reference``) and error measures and charts (``compare``)."""
