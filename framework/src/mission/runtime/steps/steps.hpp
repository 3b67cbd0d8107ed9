// Declarations and factories of the built-in steps, one file per step.
#pragma once

#include "aerondt/core/params.hpp"
#include "aerondt/interfaces/mission_step.hpp"

#include <memory>
#include <vector>

namespace aerondt::mission::detail {

std::vector<ParamDecl> approachParams();
std::unique_ptr<MissionStep> makeApproach(const ParamSet& p);

std::vector<ParamDecl> prepareContactParams();
std::unique_ptr<MissionStep> makePrepareContact(const ParamSet& p);

std::vector<ParamDecl> moveForwardParams();
std::unique_ptr<MissionStep> makeMoveForward(const ParamSet& p);

std::vector<ParamDecl> measureParams();
std::unique_ptr<MissionStep> makeMeasure(const ParamSet& p);

std::vector<ParamDecl> detachParams();
std::unique_ptr<MissionStep> makeDetach(const ParamSet& p);

std::vector<ParamDecl> identifyParams();
std::unique_ptr<MissionStep> makeIdentify(const ParamSet& p);

std::vector<ParamDecl> hoverParams();
std::unique_ptr<MissionStep> makeHover(const ParamSet& p);
std::unique_ptr<MissionStep> makeWait(const ParamSet& p);

std::vector<ParamDecl> returnHomeParams();
std::unique_ptr<MissionStep> makeReturnHome(const ParamSet& p);

std::vector<ParamDecl> landParams();
std::unique_ptr<MissionStep> makeLand(const ParamSet& p);

}  // namespace aerondt::mission::detail
