/* sim_specs.h -- small spacecraft specs written for the simulator tests (not read from data/).
 *
 * SPEC_FLEX: a rigid bus (off-centre centre of mass, full inertia tensor), a flexible solar array
 * on a torque-driven SADM joint (two modes given by their participation factors, the angle a
 * varying parameter sigma_SA = tan(theta/4)), two reaction wheels with skewed axes and offset
 * centres (speeds RW1_speed, RW2_speed), and a payload on a 6-dof isolator (a rigid body on the
 * isolator's moving plate). The array's residual mass D_P - L_P^T L_P is positive definite
 * (the (z, rx) block [[25, 40], [40, 76]], the (x, rz) block [[34, -60], [-60, 120]]).
 * DAMPING is substituted as the modal, joint and isolator damping (0 for the conservation tests).
 *
 * SPEC_WHEEL: a rigid bus with its centre of mass at its origin and diagonal inertia, one wheel
 * along z at the origin: the closed-form case; a gyro and a star tracker whose frames are the bus
 * frame turned 90 degrees about x, and the wheel's tachometer.
 */
#ifndef TITOP_TESTS_SIM_SPECS_H
#define TITOP_TESTS_SIM_SPECS_H

#define SPEC_FLEX(DAMPING)                                                                                      \
  "{\"titop\": 1, \"name\": \"simtest\",\n"                                                                     \
  " \"parameters\": {\n"                                                                                        \
  "   \"sigma_SA\": {\"nominal\": 0, \"range\": [-1, 1], \"kind\": \"varying\"},\n"                              \
  "   \"RW1_speed\": {\"nominal\": 100, \"range\": [-400, 400], \"kind\": \"varying\", \"unit\": \"rad/s\"},\n"   \
  "   \"RW2_speed\": {\"nominal\": -50, \"range\": [-400, 400], \"kind\": \"varying\", \"unit\": \"rad/s\"},\n"   \
  "   \"m_B\": {\"nominal\": 800, \"percent\": 10, \"unit\": \"kg\"}},\n"                                        \
  " \"bodies\": [\n"                                                                                            \
  "  {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": \"m_B\", \"cog\": [0.02, -0.01, 0.03],\n"                \
  "   \"inertia\": [600, 500, 400, 5, -3, 2],\n"                                                                 \
  "   \"ports\": {\"sa\": [0, 1.2, 0.1], \"rw1\": [0.3, 0.2, -0.4], \"rw2\": [-0.3, 0.1, -0.4], \"iso\": [0, 0, 0.9]}},\n" \
  "  {\"name\": \"sa\", \"type\": \"flexible\", \"parent\": \"bus\", \"port\": \"sa\",\n"                         \
  "   \"orientation\": {\"axis\": [0, 0, 1], \"angle\": 0.1},\n"                                                   \
  "   \"mass\": 50, \"cog\": [0, 2, 0], \"inertia\": [20, 1, 20],\n"                                                \
  "   \"modes\": {\"omega\": [5, 12], \"damping\": " #DAMPING ",\n"                                                 \
  "     \"participation\": [[0, 0, 5, 12, 0, 0], [4, 0, 0, 0, 0, -10]]},\n"                                       \
  "   \"joint\": {\"axis\": [0, 1, 0], \"mode\": \"torque\", \"sigma\": \"sigma_SA\", \"stiffness\": 30,\n"         \
  "     \"damping\": " #DAMPING "}},\n"                                                                           \
  "  {\"name\": \"rw1\", \"type\": \"wheel\", \"parent\": \"bus\", \"port\": \"rw1\", \"axis\": [0.6, 0, 0.8],\n"   \
  "   \"center\": [0, 0.01, 0.05], \"mass\": 5, \"axial_inertia\": 0.05, \"transverse_inertia\": 0.03,\n"           \
  "   \"speed\": \"RW1_speed\"},\n"                                                                                \
  "  {\"name\": \"rw2\", \"type\": \"wheel\", \"parent\": \"bus\", \"port\": \"rw2\", \"axis\": [0, 0.8, -0.6],\n"  \
  "   \"orientation\": {\"axis\": [1, 0, 0], \"angle\": 0.3},\n"                                                   \
  "   \"center\": [0, 0, 0.06], \"mass\": 4, \"axial_inertia\": 0.04, \"transverse_inertia\": 0.025,\n"             \
  "   \"speed\": \"RW2_speed\"},\n"                                                                                \
  "  {\"name\": \"iso\", \"type\": \"isolator\", \"parent\": \"bus\", \"port\": \"iso\", \"center\": [0, 0, 0.1],\n" \
  "   \"stiffness\": [4000, 4500, 6000, 300, 350, 400],\n"                                                          \
  "   \"damping\": [\"" #DAMPING "*100\", \"" #DAMPING "*100\", \"" #DAMPING "*100\", \"" #DAMPING "*10\",\n"         \
  "     \"" #DAMPING "*10\", \"" #DAMPING "*10\"],\n"                                                               \
  "   \"mass\": 10, \"cog\": [0.01, 0, 0.15], \"inertia\": [0.5, 0.6, 0.8],\n"                                       \
  "   \"ports\": {\"top\": [0, 0, 0.2]}},\n"                                                                         \
  "  {\"name\": \"pl\", \"type\": \"rigid\", \"parent\": \"iso\", \"port\": \"top\", \"mass\": 40,\n"               \
  "   \"cog\": [0, 0.02, 0.4], \"inertia\": [3, 3.5, 2, 0.1, 0, 0]}\n"                                               \
  " ]}\n"

#define SPEC_WHEEL                                                                                              \
  "{\"titop\": 1, \"name\": \"wheeltest\",\n"                                                                   \
  " \"bodies\": [\n"                                                                                            \
  "  {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 250, 200],\n"                     \
  "   \"ports\": {\"rw\": [0, 0, 0]}},\n"                                                                          \
  "  {\"name\": \"rw\", \"type\": \"wheel\", \"parent\": \"bus\", \"port\": \"rw\", \"axis\": [0, 0, 1],\n"        \
  "   \"mass\": 6, \"axial_inertia\": 0.08, \"transverse_inertia\": 0.05, \"speed\": 50}\n"                          \
  " ],\n"                                                                                                        \
  " \"sensors\": [\n"                                                                                            \
  "  {\"name\": \"GYR\", \"type\": \"gyro\", \"body\": \"bus\", \"position\": [0.1, 0, 0],\n"                      \
  "   \"orientation\": {\"axis\": [1, 0, 0], \"angle\": \"90*deg\"}},\n"                                            \
  "  {\"name\": \"STR\", \"type\": \"star_tracker\", \"body\": \"bus\", \"position\": [0, 0.2, 0],\n"             \
  "   \"orientation\": {\"axis\": [1, 0, 0], \"angle\": \"90*deg\"}},\n"                                            \
  "  {\"name\": \"TACH\", \"type\": \"tachometer\", \"wheel\": \"rw\"}]}\n"

/* SPEC_ARM: a rigid bus and a flexible arm on a sprung free joint about its x axis, three modes
 * (bending in y and z, torsion; each residual block positive definite), mode shapes at two ports:
 * a rigid tip body (turned 0.2 rad about z) on "tip", a gyro on "mid". */
#define SPEC_ARM(DAMPING)                                                                                       \
  "{\"titop\": 1, \"name\": \"armtest\",\n"                                                                   \
  " \"bodies\": [\n"                                                                                            \
  "  {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 300, \"cog\": [0.01, 0.02, -0.01],\n"                     \
  "   \"inertia\": [120, 100, 90, 2, -1, 1], \"ports\": {\"arm\": [0.6, 0, 0.1]}},\n"                              \
  "  {\"name\": \"arm\", \"type\": \"flexible\", \"parent\": \"bus\", \"port\": \"arm\",\n"                       \
  "   \"mass\": 20, \"cog\": [1.5, 0, 0], \"inertia\": [0.5, 8, 8], \"ports\": {\"tip\": [3, 0, 0], \"mid\": [1.5, 0, 0]},\n" \
  "   \"modes\": {\"omega\": [4, 6, 20], \"damping\": " #DAMPING ",\n"                                              \
  "     \"participation\": [[0, 3, 0, 0, 0, 5.5], [0, 0, 3, 0, -5.5, 0], [0, 0, 0, 0.5, 0, 0]],\n"                  \
  "     \"shapes\": {\"tip\": [[0, 0.8, 0, 0, 0, 0.4], [0, 0, 0.8, 0, -0.4, 0], [0, 0, 0, 1.2, 0, 0]],\n"            \
  "                \"mid\": [[0, 0.3, 0, 0, 0, 0.3], [0, 0, 0.3, 0, -0.3, 0], [0, 0, 0, 0.6, 0, 0]]}},\n"          \
  "   \"joint\": {\"axis\": [1, 0, 0], \"mode\": \"free\", \"angle\": 0.4, \"stiffness\": 40, \"damping\": " #DAMPING "}},\n" \
  "  {\"name\": \"tm\", \"type\": \"rigid\", \"parent\": \"arm\", \"port\": \"tip\", \"mass\": 5, \"cog\": [0.1, 0, 0],\n" \
  "   \"inertia\": [0.2, 0.3, 0.3], \"orientation\": {\"axis\": [0, 0, 1], \"angle\": 0.2}}\n"                   \
  " ],\n"                                                                                                        \
  " \"sensors\": [{\"name\": \"GARM\", \"type\": \"gyro\", \"body\": \"arm\", \"port\": \"mid\"}]}\n"

#endif
