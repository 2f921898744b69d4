"""The demonstration dataset of ThinkTwice's students (SPEC §7 "What is collected for students").

Modules: :mod:`~tt_data.schema` (the collection config and the one table of frame fields),
:mod:`~tt_data.episode` (one HDF5 file per episode: writer, reader, LiDAR codec),
:mod:`~tt_data.index` (``index.json``), :mod:`~tt_data.dataset` (the torch ``Dataset``; imports no
agent code), :mod:`~tt_data.teacher_io` (the one door to the teacher package),
:mod:`~tt_data.driver` (``roach_eb``: teacher + emergency brake), :mod:`~tt_data.record` (one
episode), :mod:`~tt_data.collect` (the plan, workers, Ray, resume), :mod:`~tt_data.stats`,
:mod:`~tt_data.show`, :mod:`~tt_data.minari_export`, :mod:`~tt_data.cli`. See ``docs/dataset.md``.
"""
