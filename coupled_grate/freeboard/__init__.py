"""The gas space above the bed (issue 6, in progress): radiation by P1 (radiation.py) and by
discrete ordinates (ordinates.py), the potential flow (flow.py), species and energy with the
chemistry split step (gas.py)."""
