"""Files written by derivations/generate.py. Do not edit; tests/test_generated.py checks them."""
