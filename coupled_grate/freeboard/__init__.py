"""The gas space above the bed (issue 6, in progress): so far P1 radiation (radiation.py) and the
potential flow (flow.py), on FiPy meshes."""
