"""Methods a researcher would pick instead of the deduction, behind one interface.

``fit(training demonstrations) -> model``; ``generate(model, objects, start, end) ->
Generation`` (an (L, 7) tool trajectory, and the delicate ranges and events where the method
has them). ``DeductionMethod`` puts ``deduction`` behind the same interface. Imports
``deduction``'s data types, never ``sim``.
"""

from baselines.interface import DeductionMethod, Generation, Method
from baselines.nearest import MimicGenMethod, RawNearestMethod
from baselines.segment_dmp import OracleSegmentDMPMethod, SegmentDMPMethod
from baselines.tpgmm import TPGMMMethod

__all__ = [
    "DeductionMethod",
    "Generation",
    "Method",
    "MimicGenMethod",
    "OracleSegmentDMPMethod",
    "RawNearestMethod",
    "SegmentDMPMethod",
    "TPGMMMethod",
]
