"""dexmo: dexterous mobility with the control basis (Kuindersma et al., ICAR 2009)."""

__version__ = "0.1.0"
