# The simulated cell. render/ (OSMesa depth camera) is its own library, cb_render; the Bullet
# cloth world, actions, snapshots and SimCell form cb_sim.
cb_add_subdirs(render)
# cb_sim is defined below once its sources exist.
