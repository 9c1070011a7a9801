"""`derive view`: the arms in the browser (viser), built from the generated URDF (docs/view.md).

* ``parser``: the command line only (cheap to import: building the CLI costs no viser);
* ``command``: checks the inputs, then builds the scene and serves it (or, with --check, exits);
* ``scene``: one arm's URDF geometry in a viser scene, its base and tool frames, the tool pose read
  back from the scene's own frames;
* ``track``: the IK target's follower, the compiled ade_ik seeded at the current pose;
* ``record``: a `derive sim --record` file, read, checked and sampled for playback;
* ``app``: the page: joint sliders, the tool position, the IK target, playback, the workspace shell.

Imports the emitters (the URDF) and the compiled library; nothing imports it but the CLI.
"""
