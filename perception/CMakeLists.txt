# The shared perception core, one library per stage group (each folder owns its CMakeLists):
#   surface/   cb_perception_surface   fit, derivatives, curvatures, shape index, ridges, contours
#   wrinkles/  cb_perception_wrinkles  tracking, grouping, splitting, triplets, grasp candidates
#   baseline/  cb_perception_baseline  clustering baseline (thesis 3.4)
#   flatness/  cb_perception_flatness  global / local flatness, coverage
# and cb_perception (this folder's parse.cpp etc.) which composes them.
cb_add_subdirs(surface wrinkles baseline flatness)
