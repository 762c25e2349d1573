# module polytope: sources are added as the module is written
