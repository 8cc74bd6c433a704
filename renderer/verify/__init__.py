"""The statistical kit: hypothesis tests with their p-values, χ² goodness of fit of samplers,
image metrics and the per-pixel image test.

`stats.py` (Šidák, z/t tests, two-sample tests) imports nothing else of the kit; `chi2.py`
(χ² on the sphere and the plane) builds on it; `metrics.py` (RMSE, relMSE, SSIM, the image
z-test) uses `sidak`. Import from here: `from renderer.verify import chi2_sphere, sidak`.
"""
from .chi2 import Chi2Result, chi2_from_counts, chi2_planar, chi2_sphere, plot_chi2
from .metrics import *  # noqa: F401,F403
from .metrics import __all__ as _metrics_all
from .stats import *  # noqa: F401,F403
from .stats import __all__ as _stats_all

__all__ = ["Chi2Result", "chi2_from_counts", "chi2_planar", "chi2_sphere", "plot_chi2"]
__all__ += list(_stats_all) + list(_metrics_all)
