"""Grounding referring expressions to map features across the three levels."""
