"""The commands of ``python -m deduction`` (:mod:`deduction.cli`), one concept a module.

``arguments`` holds the parser and the checks of arguments and file names before any work;
``deduce`` and ``generate`` run the two commands.
"""
