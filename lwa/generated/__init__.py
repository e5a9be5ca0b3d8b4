"""Numeric code generated from :mod:`lwa.symbolic` by derivations/generate.py (no SymPy).

The numeric layer (:mod:`lwa.theory`, :mod:`lwa.models`) evaluates these closed forms,
so it never imports SymPy; ``tests/generated/test_up_to_date.py`` fails when a copy is stale.
"""
