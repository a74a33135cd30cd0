const double unused = 1.0;
