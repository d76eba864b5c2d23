#pragma once
// Files written by VTK writers, whole or not at all: written beside their name and renamed once
// whole (io/files.hpp), with the writer's own error printing taken, so that a failure (a full
// disk) is one line from sph-vis that names the file, not VTK's multi-line log.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkNew.h>

#include "sph/io/files.hpp"

namespace sph::render {

/// Takes the error and warning messages of the VTK objects it observes, which VTK then does not
/// print: per object, so writers on different threads share no switch (VTK's global one would be
/// a data race). The callers check the objects' error codes themselves.
class VtkMessageCatcher : public vtkCommand {
public:
    static VtkMessageCatcher* New() { return new VtkMessageCatcher; }
    void Execute(vtkObject*, unsigned long, void*) override {}
    void watch(vtkObject& object) {
        object.AddObserver(vtkCommand::ErrorEvent, this);
        object.AddObserver(vtkCommand::WarningEvent, this);
    }
};

/// What a VTK error code means for a user ("the disk is full"), for the one-line message.
std::string describe_vtk_write_error(unsigned long code);

/// Runs `writer` (its input already set) into `file` through its partial path. Throws
/// std::runtime_error naming the file.
template <typename Writer>
void write_whole(Writer& writer, const std::filesystem::path& file) {
    const auto partial = partial_path(file);
    writer.SetFileName(partial.c_str());
    bool written = true;
    vtkNew<VtkMessageCatcher> quiet;
    quiet->watch(writer);
    quiet->watch(*writer.GetExecutive());  // which reports the writer's failure again
    if constexpr (std::is_same_v<decltype(writer.Write()), void>) {
        writer.Write();
    } else {
        written = writer.Write() == 1;
    }
    const unsigned long code = writer.GetErrorCode();
    if (!written || code != 0) {
        std::error_code ignored;
        std::filesystem::remove(partial, ignored);
        throw std::runtime_error(file.string() + ": write failed" + describe_vtk_write_error(code));
    }
    publish(file);
}

}  // namespace sph::render
