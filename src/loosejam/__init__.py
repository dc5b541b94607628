"""loosejam: the loose jamming state of binary sphere packings, reproduced.

Units used everywhere in the package (documented once, here):

* lengths in units of the large-sphere diameter, d_l = 1, so d_s = R_r;
* contact stiffness eps = 1 and particle mass m = 1 (DEM);
* volume fractions, mole fractions and size ratios are dimensionless ("1").

Subpackages follow the physics: ``theory`` (Zaccone scheme, closures),
``dem`` (the soft-sphere engine), ``analysis`` (observables of a packing),
``jamming`` (protocols), ``figures`` (plots from datasets).
"""

__version__ = "0.1.0"
