"""Samplers (kind "sampler"), imported here to register them: independent, and stratified,
multijitter, ldsampler, orthogonal rendered as independent at Mitsuba's sample count.
"""
from .independent import IndependentSampler, RoundedSampler, rounded_sample_count

__all__ = ["IndependentSampler", "RoundedSampler", "rounded_sample_count"]
