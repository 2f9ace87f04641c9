"""eccpta: eccentric massive-black-hole binaries resolved by pulsar timing arrays.

Physics follows the corrected equation set of Truant et al. (see README, "Conventions").
All quantities are SI (seconds, Hz, metres) unless a name says otherwise.
"""

__version__ = "0.1.0"
__cite__ = (
    "Truant R. J. et al., 'Resolving the nano-Hz gravitational wave sky: the detectability "
    "of eccentric binaries with PTA experiments'"
)
