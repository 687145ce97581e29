# The integrators: their registry, the Lie–Poisson splittings, the odeint steppers, fixed steps.
atlas_core_folder()
