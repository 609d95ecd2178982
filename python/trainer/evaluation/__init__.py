"""The paper's Table I: policies evaluated over scenarios and push forces in chunks of
seeded episodes (`runner.evaluate`), locally or as Ray tasks (`distributed`), with a resumable
results file (`results`) and the Markdown table beside the paper's figures (`table`)."""
from __future__ import annotations

from .runner import evaluate, load_policies, run_chunk, summarize
from .results import RESULTS_FORMAT, ResultsFile, ResultsMismatch
from .settings import EvalSettings, PolicySpec, chunk_seed
from .table import PAPER_TABLE_I, markdown_table

__all__ = ["evaluate", "load_policies", "run_chunk", "summarize", "RESULTS_FORMAT", "ResultsFile",
           "ResultsMismatch", "EvalSettings", "PolicySpec", "chunk_seed", "PAPER_TABLE_I", "markdown_table"]
