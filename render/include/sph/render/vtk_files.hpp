#pragma once
// Files written by VTK writers, whole or not at all: written beside their name and renamed once
// whole (io/files.hpp), with the writer's own error printing taken, so that a failure (a full
// disk) is one line from sph-vis that names the file, not VTK's multi-line log.

#include <filesystem>
#include <ios>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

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

/// A VTK XML writer that writes into a stream of the caller's: VTK keeps the stream it writes to
/// in a protected member and has no setter for it, and its own string output copies the text
/// twice (into its string, then out to the caller) into fresh memory every time.
template <typename Writer>
class StreamedWriter : public Writer {
public:
    static StreamedWriter* New() {
        auto* writer = new StreamedWriter;
        writer->InitializeObjectBase();
        return writer;
    }
    /// Write() into `out`; VTK's return code. The writer keeps no pointer to `out` after.
    int write_into(std::ostream& out) {
        this->Stream = &out;
        try {
            const int result = this->Write();
            this->Stream = nullptr;
            return result;
        } catch (...) {
            this->Stream = nullptr;
            throw;
        }
    }
};

/// Runs `writer` (an XML writer, its input already set) into memory, then writes `file` in one
/// write through its partial path: to a file of its own, VTK's writer makes some 180 small writes
/// and 190 seeks (it goes back to fill in the offsets of the appended data), a system call each,
/// 1.0 of the 2.0 ms of CPU a frame's .vtp took at 651 particles. The memory is this thread's
/// and kept from one file to the next, so that a large file is neither grown by copies nor
/// faulted into fresh pages each time. Throws std::runtime_error naming the file.
template <typename Writer>
void write_whole(StreamedWriter<Writer>& writer, const std::filesystem::path& file) {
    thread_local std::string text;
    text.clear();  // keeps the capacity, which the stream below writes into
    std::ostringstream out(std::move(text), std::ios::out | std::ios::binary);
    vtkNew<VtkMessageCatcher> quiet;
    quiet->watch(writer);
    quiet->watch(*writer.GetExecutive());  // which reports the writer's failure again
    bool written = false;
    try {
        written = writer.write_into(out) == 1;
    } catch (...) {
        text = std::move(out).str();  // the buffer back, for the next file
        throw;
    }
    const unsigned long code = writer.GetErrorCode();
    text = std::move(out).str();
    if (!written || code != 0)
        throw std::runtime_error(file.string() + ": write failed" + describe_vtk_write_error(code));
    write_atomically(file, text);
}

}  // namespace sph::render
