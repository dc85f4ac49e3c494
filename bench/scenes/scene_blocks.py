"""Blocks of .prm text that the scene generators (aortic_root_scenes.py, valve_2d_scene.py) share."""

BLOOD = """  # Blood: rho 1 g/cm^3, mu 4 cP.
  set Density                = 1
  set Viscosity              = 0.04
  set Velocity degree        = 2
  set Grad-div stabilization = 1
"""


def no_slip(ids):
    return "".join(f"    subsection Boundary {i}\n      set Type = no-slip\n    end\n" for i in ids)


def circulation_boundaries(ids):
    """Fluid boundaries coupled to the 0D circulation, with backflow stabilisation."""
    return "".join(f"""    subsection Boundary {i}
      set Type                   = circulation
      set Tangential velocity    = zero
      set Backflow stabilization = 1
    end
""" for i in ids)
