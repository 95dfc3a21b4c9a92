"""Case-file texts shared by tests in several folders (imported as ``case_texts``: pytest puts
``tests/`` on the import path through its conftest)."""

#: A short quasi-steady free flight of Parantica sita B (one prescribed lead-in flap, then one
#: free flap, 40 steps per flap): the orbit search, stability and control tests trim it.
QUASI_STEADY_FREE_FLIGHT = """
name = "qs_free"
mode = "free_flight"
[animal]
preset = "parantica_sita_b"
[flow]
speed_m_s = 1.6
[thorax]
trajectory = "yokoyama2013_default"
pitch_deg = 20.0
[aerodynamics]
model = "quasi_steady"
n_span = 4
[time]
flaps = 2
steps_per_flap = 40
[free_flight]
prescribed_flaps = 1
"""
