"""Physical constants in SI units, taken from astropy (CODATA 2018 / IAU 2015)."""

from astropy import constants as _const
from astropy import units as _u

G = _const.G.si.value  #: gravitational constant [m^3 kg^-1 s^-2]
C = _const.c.si.value  #: speed of light [m/s]
MSUN = _const.M_sun.si.value  #: solar mass [kg]
PC = _const.pc.si.value  #: parsec [m]
MPC = 1e6 * PC  #: megaparsec [m]
YR = (1 * _u.yr).to_value(_u.s)  #: Julian year, 365.25 d [s] (hasasia's yr_sec)
DAY = 86400.0  #: day [s]
F_YR = 1.0 / YR  #: 1/yr [Hz]
TSUN = G * MSUN / C**3  #: G Msun / c^3 [s]
