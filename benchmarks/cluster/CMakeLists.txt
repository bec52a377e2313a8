# cb_cluster: the Slurm job scripts of a sharded study (docs/cluster.md). Text only: submitting
# is the command line's (apps/clothbench/cluster_commands.cpp).
add_library(cb_cluster slurm.cpp)
target_include_directories(cb_cluster PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_cluster PUBLIC cb_cell)
cb_warnings(cb_cluster)
