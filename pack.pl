% SWI-Prolog pack metadata (see pack_install/1). The foreign library domus_pl is built with
% CMake (CMakeLists.txt at the root); prolog/domus.pl finds it in lib/<arch>/ of the pack.
name(domus).
version('0.1.0').
title('Domus: recognise furniture components from one RGB-D view').
keywords([robotics, 'point cloud', 'RGB-D', furniture, 'knowledge base']).
author('Domus maintainers', 'maintainers@users.noreply.domus.example').
% PLACEHOLDER: the project has no public URL yet; replace before publishing the pack.
home('https://github.com/domus-kb/domus').
