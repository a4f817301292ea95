"""Wave-energy sinks, one module per source, each a set of small pure functions.

* :mod:`.vegetation` -- rigid-element drag dissipation: Dalrymple et al. (1984) for regular waves,
  Mendez & Losada (2004) applied as SWAN's source term (Suzuki et al. 2012), and the
  frequency-resolved form of Jacobsen et al. (2019).
* :mod:`.breaking` -- depth-induced breaking: Battjes & Janssen (1978), Thornton & Guza (1983).
* :mod:`.friction` -- bottom friction: JONSWAP constant (Hasselmann et al. 1973), Madsen et al. (1988).

All functions return dissipation per unit bed area in W m-2 (totals) or W m-2 Hz-1 (per
frequency) for the water density ``rho`` given. The transect integrator (:mod:`canopy._kernel`)
evaluates the same equations in compiled form; the tests hold the two to 1e-10.
"""
from . import breaking, friction, vegetation

__all__ = ["breaking", "friction", "vegetation"]
