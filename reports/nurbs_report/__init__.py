"""nurbs-report: HTML and Markdown comparison reports from what nurbs-verify and nurbs-bench wrote.

Modules: inputs (reading the tools' files), tables (rows and headers), figures (matplotlib),
compare (two benchmark runs), render (each section once, to Markdown and HTML), cli (the
command). Runs on Debian's interpreter with python3-matplotlib, python3-numpy, python3-scipy.
"""
