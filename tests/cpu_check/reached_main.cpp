// main of the cpu_check_refuses test program (tests/CMakeLists.txt): the start-up CPU check must stop the program
// before it gets here.
#include <cstdio>

int main()
{
    std::puts("main reached");
    return 0;
}
