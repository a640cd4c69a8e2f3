# Libraries both processes use, one target each. Dependencies point down:
# (face, render, appearance, codec, transport) → motor → base → proto.
add_subdirectory(base)
add_subdirectory(motor)
add_subdirectory(face)
add_subdirectory(render)
add_subdirectory(appearance)
add_subdirectory(codec)
add_subdirectory(audio)
add_subdirectory(transport)
add_subdirectory(call)
