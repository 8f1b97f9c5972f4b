"""Study texts the tests write: small, fast studies of the closed-form Euler beam kind."""

#: A one-case ``euler_beam`` study; ``.format(name=..., length=...)`` [m].
EULER_STUDY = """[study]
name = "{name}"
kind = "euler_beam"
outputs = ["modes"]

[defaults]
E = 180e9
I = 3.356e-13
rho = 7850.0
A = 3.461e-6
n_modes = 2
bc = "free-free"

[[case]]
id = "a"
L = {length}
"""
