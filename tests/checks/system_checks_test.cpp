// The checks every system gets (hion/checks/system_checks.h), on every system of the registry
// (model::KnownSystems): a system added to it is checked without being listed here.
#include "hion/checks/system_checks.h"
#include "hion/model/systems.h"

namespace hion::checks {
namespace {

INSTANTIATE_TYPED_TEST_SUITE_P(Shipped, SystemChecks, TypesOf<model::KnownSystems>::type,
                               SystemName);

}  // namespace
}  // namespace hion::checks
