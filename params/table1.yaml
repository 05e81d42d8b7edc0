# Table I of the quartic paper: m = 50 kg, ℓ0 = 1 m, μ = 0.5, δ = 0.1 m, ε = 5 m⁻² (Fig. 6).
# The printed α = 0.03 m does not reproduce the printed results; ω = 6π s⁻¹ does
# (α = g/ω² ≈ 0.02761 m), so k = m·ω² = 50·(6π)² N/m. Other rows: -p energy_regulation:=10
# Initial touchdown state of the table: --iterate-from 0,2.5,0,-4.46
quartic_gait_node:
  ros__parameters:
    mass: 50.0
    leg_length: 1.0
    stiffness: 17765.287921960844
    energy_regulation: 5.0
    amplitude: 0.1
    vbla_mu: 0.5
    gravity: 9.81
