#pragma once
// The names enum settings take in the settings JSON, shared by the reader, the writer and the
// range table (docs/settings.md).

#include <array>
#include <string_view>
#include <utility>

#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::pipeline {

// Names of enum values in the JSON.
template <class E>
struct EnumNames;
template <>
struct EnumNames<control::ControllerMode> {
    static constexpr std::array<std::pair<control::ControllerMode, std::string_view>, 3> kNames{
        {{control::ControllerMode::Paper, "paper"},
         {control::ControllerMode::PaperAsCoded, "paper-as-coded"},
         {control::ControllerMode::Adaptive, "adaptive"}}};
};
template <>
struct EnumNames<control::PathFollowing> {
    static constexpr std::array<std::pair<control::PathFollowing, std::string_view>, 2> kNames{
        {{control::PathFollowing::NodeByNode, "node-by-node"},
         {control::PathFollowing::PurePursuit, "pure-pursuit"}}};
};
template <>
struct EnumNames<control::EndOfPath> {
    static constexpr std::array<std::pair<control::EndOfPath, std::string_view>, 2> kNames{
        {{control::EndOfPath::Hold, "hold"}, {control::EndOfPath::Stop, "stop"}}};
};
template <>
struct EnumNames<control::VelocityNoiseModel> {
    static constexpr std::array<std::pair<control::VelocityNoiseModel, std::string_view>, 2> kNames{
        {{control::VelocityNoiseModel::IndependentSteps, "independent-steps"},
         {control::VelocityNoiseModel::Covariance, "covariance"}}};
};
template <>
struct EnumNames<vision::Polarity> {
    static constexpr std::array<std::pair<vision::Polarity, std::string_view>, 3> kNames{
        {{vision::Polarity::Dark, "dark"},
         {vision::Polarity::Bright, "bright"},
         {vision::Polarity::Auto, "auto"}}};
};
template <>
struct EnumNames<vision::Channel> {
    static constexpr std::array<std::pair<vision::Channel, std::string_view>, 4> kNames{
        {{vision::Channel::Gray, "gray"},
         {vision::Channel::Red, "red"},
         {vision::Channel::Green, "green"},
         {vision::Channel::Blue, "blue"}}};
};
template <>
struct EnumNames<vision::Refinement> {
    static constexpr std::array<std::pair<vision::Refinement, std::string_view>, 2> kNames{
        {{vision::Refinement::RadialSymmetry, "radial-symmetry"},
         {vision::Refinement::MaskedCentroid, "masked-centroid"}}};
};
template <>
struct EnumNames<DetectorOrigin> {
    static constexpr std::array<std::pair<DetectorOrigin, std::string_view>, 3> kNames{
        {{DetectorOrigin::Defaults, "defaults"},
         {DetectorOrigin::Estimated, "estimated"},
         {DetectorOrigin::Chosen, "chosen"}}};
};
template <>
struct EnumNames<sim::SimulatedColor> {
    static constexpr std::array<std::pair<sim::SimulatedColor, std::string_view>, 2> kNames{
        {{sim::SimulatedColor::Mono8, "mono8"}, {sim::SimulatedColor::Bgr8, "bgr8"}}};
};

template <>
struct EnumNames<FieldMode> {
    static constexpr std::array<std::pair<FieldMode, std::string_view>, 5> kNames{
        {{FieldMode::ClosedLoop, "closed-loop"},
         {FieldMode::Manual, "manual"},
         {FieldMode::Rolling, "rolling"},
         {FieldMode::ClosedLoopRolling, "closed-loop-rolling"},
         {FieldMode::Scripted, "scripted"}}};
};

template <>
struct EnumNames<sim::MagneticModelKind> {
    static constexpr std::array<std::pair<sim::MagneticModelKind, std::string_view>, 2> kNames{
        {{sim::MagneticModelKind::Dipole, "dipole"}, {sim::MagneticModelKind::Induced, "induced"}}};
};

template <class E>
constexpr bool kIsNamedEnum = requires {
    EnumNames<E>::kNames;
};

}  // namespace microsteer::pipeline
