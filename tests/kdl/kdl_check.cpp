// KDL forward kinematics and Jacobian of a URDF chain, parsed with kdl_parser (the parser MoveIt's
// default KDL kinematics plugin uses). Usage: kdl_check URDF BASE_LINK TIP_LINK < q-lines
// Each input line: the chain's joint values (rad). Each output line: the tip pose as 12 numbers
// (3x4 [R | p], row-major, m) then the 6xN Jacobian (rows vx vy vz wx wy wz, base frame), row-major.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

int main(int argc, char **argv) {
    if (argc != 4) { std::fprintf(stderr, "usage: kdl_check URDF BASE TIP\n"); return 2; }
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(argv[1], tree)) { std::fprintf(stderr, "kdl_parser failed\n"); return 1; }
    KDL::Chain chain;
    if (!tree.getChain(argv[2], argv[3], chain)) { std::fprintf(stderr, "no chain %s -> %s\n", argv[2], argv[3]); return 1; }
    const unsigned n = chain.getNrOfJoints();
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    std::string line;
    while (std::getline(std::cin, line)) {
        std::istringstream in(line);
        KDL::JntArray q(n);
        for (unsigned i = 0; i < n; ++i) in >> q(i);
        KDL::Frame f;
        KDL::Jacobian j(n);
        if (fk.JntToCart(q, f) < 0 || jac.JntToJac(q, j) < 0) return 1;
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) std::printf("%.17g ", f.M(r, c));
            std::printf("%.17g ", f.p(r));
        }
        for (int r = 0; r < 6; ++r)
            for (unsigned c = 0; c < n; ++c) std::printf("%.17g ", j(r, c));
        std::printf("\n");
    }
    return 0;
}
