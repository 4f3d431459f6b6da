//! Closed-form geodesic for G = αI, eqs. (15)–(18).
