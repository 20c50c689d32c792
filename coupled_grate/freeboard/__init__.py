"""The gas space above the bed (issue 6, in progress): so far the P1 radiation solver."""
