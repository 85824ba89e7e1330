"""Physical constants, one home each: gravity, the densities of water and air, the standard
atmosphere. SI units; each value names its source. Material data (steel, ...) are in
:mod:`sizing.materials`, not here.
"""
from __future__ import annotations

#: Gravitational acceleration, m/s^2: the thesis's value (Zhang 2014, Tables 5.1.1-5.3.1 and
#: ``imp3.m``); the standard value is 9.80665 (CGPM 1901, 3rd General Conference).
GRAVITY_M_S2 = 9.81

#: Sea water density, kg/m^3: the thesis's value (Table 4.2.1); ITTC Recommended Procedure
#: 7.5-02-01-03 (2011, fresh water and seawater properties) gives about 1026 at 15 C and a
#: salinity of 35 g/kg.
SEA_WATER_DENSITY_KG_M3 = 1025.0

#: Fresh water density, kg/m^3, rounded: 999.1 at 15 C, 999.97 at its maximum near 4 C
#: (ITTC 7.5-02-01-03, 2011).
FRESH_WATER_DENSITY_KG_M3 = 1000.0

#: Air density at sea level, kg/m^3: ICAO / ISO 2533:1975 standard atmosphere (15 C, 101325 Pa).
AIR_DENSITY_KG_M3 = 1.225

#: Standard sea-level atmospheric pressure, Pa (ISO 2533:1975).
STANDARD_PRESSURE_PA = 101325.0

#: Specific gas constant of dry air, J/(kg K): R / M_air = 8.314462 / 0.0289652 (ISO 2533:1975).
AIR_GAS_CONSTANT_J_KGK = 287.05

#: Dynamic viscosity of air at 20 C, Pa s (Sutherland's law with the ISO 2533:1975 constants
#: gives 1.81e-5).
AIR_VISCOSITY_20C_PA_S = 1.81e-5

#: 20 C in kelvin, K.
ROOM_TEMPERATURE_K = 293.15

#: Water at 15 C for viscous roll damping, ITTC Recommended Procedure 7.5-02-01-03 "Fresh Water
#: and Seawater Properties" (2011): density kg/m^3 and kinematic viscosity m^2/s (sea water of
#: salinity 35 g/kg).
FRESH_WATER_15C_DENSITY_KG_M3 = 999.10
FRESH_WATER_15C_VISCOSITY_M2_S = 1.1386e-6
SEA_WATER_15C_DENSITY_KG_M3 = 1026.02
SEA_WATER_15C_VISCOSITY_M2_S = 1.1892e-6
