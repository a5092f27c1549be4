"""Slip control: rule-based ABS on a hydraulic modulator, PI and sliding-mode slip laws, the
friction estimate that moves their target, and traction control.
"""
