// The effect library's registration: one line per effect, in the order `fit --list-effects`
// prints them and the fit tries them. Each line names the file core/effects/NAME.cpp, whose
// NAME_effect() returns the effect's EffectInfo (core/effects.hpp includes this list twice: to
// declare the factories and to build effect_library()).
ROUGHGAS_EFFECT(air_drag_linear)
ROUGHGAS_EFFECT(air_drag_quadratic)
ROUGHGAS_EFFECT(rolling_resistance)
ROUGHGAS_EFFECT(torsional_friction)
ROUGHGAS_EFFECT(velocity_dependent_restitution)
ROUGHGAS_EFFECT(wall_dissipation)
ROUGHGAS_EFFECT(residual_acceleration)
ROUGHGAS_EFFECT(clustering)
