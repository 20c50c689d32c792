"""The gas space above the bed (issue 6, in progress): so far radiation by P1 (radiation.py) and by
discrete ordinates (ordinates.py), and the potential flow (flow.py)."""
