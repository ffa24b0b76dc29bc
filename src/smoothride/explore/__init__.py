"""``smoothride explore``: design a valve by hand in the browser and see the jolt change (issue 19).

Needs the optional extra ``pip install "smoothride[explore]"`` (Panel, on a Bokeh server). :mod:`.design_state`,
:mod:`.response_state` and :mod:`.concepts_state` compute (plain Python, no Panel; :mod:`.benchmark_reader`
reads the benchmark's document back, :mod:`.common` holds their shared helpers), :mod:`.views` shows,
:mod:`.app` serves.
"""
