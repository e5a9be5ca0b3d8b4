"""Files written by derivations/generate.py.

Do not edit; tests/generated/test_up_to_date.py checks them.
"""
