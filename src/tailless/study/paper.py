"""The paper's published numbers (Park et al. 2017, Tables 2, 6, 7, 9 and the modes of
Sec. V), which the report sets beside ours where the study file asks for them (``paper:
true``, its conditions 'trim', 'climb' and 'sideslip') and the aircraft is the ICE 101. The
paper's study itself is a study file, ``park2017.yaml`` (:mod:`.config`)."""

from __future__ import annotations

PAPER = {
    "table2": {"panel": {"CN": 0.122787, "CA": -0.0005133},
               "Euler": {"CN": 0.122184, "CA": -0.0044026},
               "RANS": {"CN": 0.123002, "CA": 0.0030484}},
    "table6": {"panel": {"Cm_zero_lift": 0.000490843, "Cm_alpha": -0.0003982},
               "RANS": {"Cm_zero_lift": 0.000632694, "Cm_alpha": -0.02043265}},
    "table7_trim_rans": {"CA": 0.00247919, "CN": 0.0419428, "Cm": -0.00056505},
    "table9_climb_rans": {"CA": -0.0184432, "CN": 0.383961, "Cm": -0.0103034},
    "modes": {"trim": "short period zeta 0.4852, frequency 0.4988 1/s; phugoid divergent "
                      "(0.0098 1/s)",
              "climb": "short period zeta 0.4981, frequency 1.5362 1/s; phugoid divergent "
                       "(0.0767 1/s)",
              "sideslip": "Dutch roll stable (eigenvalue -0.7487); spiral zeta 0.1709 at "
                          "0.2199 1/s; roll mode divergent (0.4803 1/s)"},
}


def is_paper_aircraft(aircraft) -> bool:
    """Whether ``aircraft`` is one of the built-in ICE 101 models (by its name)."""
    return aircraft.name.startswith("ICE 101")


def shows_paper(config, aircraft) -> bool:
    """Whether the report sets the paper's numbers beside the study's: the study file asks
    for them and the aircraft is the paper's."""
    return config.paper and is_paper_aircraft(aircraft)
