# module synth: sources are added as the module is written
