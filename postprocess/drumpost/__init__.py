"""drumpost: post-processing of LIGGGHTS rotating-drum runs (wet/dry binary mixing).

Modules by responsibility: :mod:`dumpio` (text dumps), :mod:`particles`, :mod:`pairs` (readers),
:mod:`species`, :mod:`geometry`, :mod:`segregation` (Gao et al. 2011, Eq. 5-7), :mod:`series`,
:mod:`stages`, :mod:`significance` (uncertainty of means, comparison rule), :mod:`plateau`,
:mod:`ensemble`, :mod:`findings` (the paper's checks), :mod:`pattern`, :mod:`forces`, :mod:`plots`,
:mod:`animate`, :mod:`validate`, :mod:`report`, :mod:`report_groups`, :mod:`writers`, :mod:`cli`.
"""

__version__ = "0.1.0"
