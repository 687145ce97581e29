# The heavy top: body and state, equations, first integrals, Milnor curvature, integrable cases.
atlas_core_folder()
