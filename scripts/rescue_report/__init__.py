"""The demo's report, in four parts: readers (the bag, the scenario, the parameters and diagnostics of the run),
metrics (trajectory errors with evo), exporters (CSV, TUM, GPX with gpxpy, KML with simplekml, plots) and report
(the Markdown text). scripts/demo_report.py runs them in that order."""
