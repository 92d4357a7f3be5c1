// The soft-contact sub-models: one line per type of core/contact/submodels/, in the order the
// scenario reference lists them; the first of each role is its default. core/contact/composition.hpp
// includes this list to build each role's std::variant, and the CMake build includes every header
// of core/contact/submodels/ (core/CMakeLists.txt).
ROUGHGAS_CONTACT_SUBMODEL(NormalHertz)
ROUGHGAS_CONTACT_SUBMODEL(NormalLinear)
ROUGHGAS_CONTACT_SUBMODEL(DampingConstantRestitution)
ROUGHGAS_CONTACT_SUBMODEL(DampingViscoelastic)
ROUGHGAS_CONTACT_SUBMODEL(TangentialSpring)
ROUGHGAS_CONTACT_SUBMODEL(TangentialViscous)
ROUGHGAS_CONTACT_SUBMODEL(RollingConstantTorque)
ROUGHGAS_CONTACT_SUBMODEL(TwistingSlidingDisc)
