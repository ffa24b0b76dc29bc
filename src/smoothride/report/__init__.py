"""What users read: HTML pages, figures, text tables and strict JSON.

matplotlib is imported only through :func:`smoothride.figures.pyplot` (the ground floor's figure
helpers, which :meth:`smoothride.response.Response.plot` uses too), and only when a figure is
drawn; the models, solvers and design functions never import it.
"""
