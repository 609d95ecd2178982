"""Analysis of results: comparisons of evaluated policies cell by cell (`compare`), the
studies' reports from training logs (`study_report`), symmetry measures of trained
policies (`symmetry`), the long run's validation curve (`validation_curve`), the studies'
manifests (`manifest`), on the statistics of `stats` (scipy.stats). A layer above
evaluation: it reads evaluation results and runs policies; the console commands
`cpgwalk compare`, `report`, `symmetry`, `curve` and `manifest` are in cli/analysis.py."""
