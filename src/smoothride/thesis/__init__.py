"""The thesis's material (F. H. Speckhart, 1966): its data, its cars, its lab rig and its design study.

- :mod:`~smoothride.thesis.data`: the measured tables, transcribed as printed (Tables 1-5);
- :mod:`~smoothride.thesis.presets`: the thesis's cars and shocks, in their printed units;
- :mod:`~smoothride.thesis.lab`: the laboratory rig of Chapter III, simulated row by row;
- :mod:`~smoothride.thesis.lab_rig`: the lab valve identified from Tables 1-2;
- :mod:`~smoothride.thesis.study`: the design study behind eq. 2.14, by full simulation
  (``thesis_design_study.toml``, shipped beside it);
- :mod:`~smoothride.thesis.analysis`: that study's refits, Sobol indices and the files that
  ``smoothride thesis-study`` writes.

The modules stand on different floors (tests/test_architecture.py): data and presets with the
cars, lab with the metrics, lab_rig, study and analysis with the workflows; this package imports
none of them.  The report that reproduces the thesis is :mod:`smoothride.reproduce`.
"""
