# Marathon pace (Table II of the quartic paper, ε = 5 m⁻²; Fig. 8, Table III).
# Designed with: quartic_gait design --speed 5.55 --mass 55.17 --leg-length 1 \
#   --contact-time 0.170 --duty-factor 0.25 --energy-regulation 5
# The printed (rounded) values of Table II are used, as in the paper's Table III.
quartic_gait_node:
  ros__parameters:
    mass: 55.17              # m [kg]
    leg_length: 1.0          # ℓ0 [m]
    stiffness: 9824.0        # k_p [N/m], eq. (18)
    energy_regulation: 5.0   # ε [1/m²], eq. (15)
    amplitude: 0.1219        # δ [m], eq. (23)
    vbla_mu: 0.493           # μ, eq. (22)
    gravity: 9.81            # g [m/s²]
